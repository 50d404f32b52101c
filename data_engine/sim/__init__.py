"""The embedded urban driving world (pure numpy, no rendering)."""
