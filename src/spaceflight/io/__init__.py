"""spaceflight.io layer."""
