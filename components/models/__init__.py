"""Maths shared by several components: rigid body, frames and rotations, allocation, PID
sample, sensor noise, polylines, and the crawl side-view model with its table."""
