"""The robot's interface hardware (Chapter IV of the thesis) and the platform's kinematics."""
