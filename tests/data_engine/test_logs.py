"""The CLIs' logging: the project's INFO lines reach the user, third-party INFO lines do not."""

import subprocess
import sys

SCRIPT = """
import logging
from data_engine.logs import configure_cli_logging
configure_cli_logging(verbose=False)
logging.getLogger("matplotlib.category").info("Using categorical units")
logging.getLogger("lerobot.datasets").info("third-party info")
logging.getLogger("data_engine.dataset.generate").info("shard written")
logging.getLogger("policy.train").info("checkpoint saved")
logging.getLogger("urllib3").warning("a third-party warning")
"""


def test_cli_logging_keeps_third_party_info_out():
    err = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, check=True).stderr
    assert "shard written" in err and "checkpoint saved" in err
    assert "a third-party warning" in err
    assert "categorical units" not in err and "third-party info" not in err
