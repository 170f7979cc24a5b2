"""The simulated plant, apart from the design model: the winch the closed loop runs (`PlantConfig`, the
``plant`` group) and its drive's command delay (`ActuatorConfig`, the ``actuator`` group)."""

from ahc.plant.actuator import ActuatorConfig, CommandQueue
from ahc.plant.delay import delay_substeps
from ahc.plant.plant import PlantConfig, build_plant

__all__ = ["ActuatorConfig", "CommandQueue", "PlantConfig", "build_plant", "delay_substeps"]
