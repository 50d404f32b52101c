"""mta-rl data engine: embedded urban driving world, sensors, expert driver and dataset recording."""

from data_engine.version import code_version, package_version

__version__ = package_version()

__all__ = ["__version__", "code_version"]
