"""mta-rl data engine: embedded urban driving world, sensors, expert driver and dataset recording."""

__version__ = "0.1.0"
