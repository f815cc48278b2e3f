"""The robot card: the default parameter values of the simulated robot with unit and source."""
