"""spaceflight.simulate layer."""
