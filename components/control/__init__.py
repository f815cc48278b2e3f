"""Controllers on the 100 Hz loop (docs/robot.md section 4): attitude and position PID cascade,
SE(3) geometric control without yaw, the ground differential-steering PID, the remote-control
receiver, the mixer and frequency drive that turn commands into module throttles, and the mode
supervisor that picks whose commands reach them."""
