"""spaceflight.cli layer."""
