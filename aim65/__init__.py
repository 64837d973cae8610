"""The AIM-65 machine: bus, CPU run loop, chips, firmware and front ends."""
