"""The robot plant: flapping-wing actuators, airframe with ground contact, crawl contact,
battery and the disturbances acting on them."""
