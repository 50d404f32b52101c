"""Sensors: the pybullet scene built from the world, three RGB cameras and a LiDAR.

``data_engine.sim`` never imports this package; sensors only draw what the world holds.
"""
