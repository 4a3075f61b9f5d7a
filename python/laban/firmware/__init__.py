"""The Laban firmware seen from the host: its serial protocol (protocol) and the
simulated board that runs the real firmware binary in simavr (sim)."""
