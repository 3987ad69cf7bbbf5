"""spaceflight.plots layer."""
