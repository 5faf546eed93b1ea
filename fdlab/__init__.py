"""fdlab."""
