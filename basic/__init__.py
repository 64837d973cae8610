"""Our AIM 65 BASIC V1.1: the 6502 source, its build, and the host tokeniser/lister."""
