"""Front ends that drive a Machine: scripted (keys from a file) and the interactive terminal."""
