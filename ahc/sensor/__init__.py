"""What the controller is told of the winch heave: the motion sensor's delay and scale (`SensorConfig`,
the ``sensor`` group)."""

from ahc.sensor.sensor import SENSOR_KINDS, SensorConfig, delayed_record, sensed_heave

__all__ = ["SENSOR_KINDS", "SensorConfig", "delayed_record", "sensed_heave"]
