"""latctl host tools (Python): everything around the C controller that runs on a PC."""
