"""spaceflight.analysis layer."""
