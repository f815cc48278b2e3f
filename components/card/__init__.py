"""The robot card: the default parameter values of the simulated robot with unit and source.

``robot`` is its entry point, with every value by name; the modules beside it hold the values
by concern, each with its derivation.
"""
