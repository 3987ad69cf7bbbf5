"""spaceflight.vehicle layer."""
