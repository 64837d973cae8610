"""Models of the AIM 65's chips and of the devices wired to their pins."""
