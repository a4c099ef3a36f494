"""Highway double lane change (3.5 m) at 100 km/h, transitions sized for 3 m/s²."""
from .base import highway_dlc

SCENARIO = highway_dlc(100, duration_s=12.0)
