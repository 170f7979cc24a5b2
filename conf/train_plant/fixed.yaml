# Every training episode on the design model (`winch`), with the sensor and actuator groups as they are.
kind: fixed
