"""spaceflight.control layer."""
