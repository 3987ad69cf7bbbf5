"""spaceflight.guidance layer."""
