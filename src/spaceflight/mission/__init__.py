"""spaceflight.mission layer."""
