"""LeRobot v3.0 datasets: schema, recorder, generation, validation, mcap export."""
