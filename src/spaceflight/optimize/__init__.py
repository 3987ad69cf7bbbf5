"""spaceflight.optimize layer."""
