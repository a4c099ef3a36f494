"""The vehicle emulator: a dynamic bicycle model behind an EPS-like actuator, talking CAN.

bicycle.py   the vehicle (dynamic single-track model, RK4)
actuator.py  the steering actuator (transport delay, first-order lag, rate and angle limits)
sensors.py   what the vehicle reports (optionally with Gaussian noise)
plant.py     bicycle + actuator + sensors advanced together, one control period at a time
canio.py     the CAN side: input frames with counters and CRC, STEERING_CMD/LATCTL_STATUS in
cli.py       `latctl-emu`
"""
