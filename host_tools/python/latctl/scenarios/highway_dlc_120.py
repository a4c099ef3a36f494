"""Highway double lane change (3.5 m) at 120 km/h, transitions sized for 3 m/s²."""
from .base import highway_dlc

SCENARIO = highway_dlc(120, duration_s=11.0)
