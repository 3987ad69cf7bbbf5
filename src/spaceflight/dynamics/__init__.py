"""spaceflight.dynamics layer."""
