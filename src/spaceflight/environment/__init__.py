"""spaceflight.environment layer."""
