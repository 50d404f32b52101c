"""What a user sees from a generation: our progress and log lines, not libav / datasets / matplotlib noise."""

import os
import subprocess
import sys

ENCODE = """
import sys
import av, numpy as np
if sys.argv[1] == "quiet":
    from data_engine.dataset.libav import quiet_libav
    assert quiet_libav()
av.logging.restore_default_callback()  # what LeRobot's encoder does after every file
out = av.open(sys.argv[2], "w")
stream = out.add_stream("libx264", rate=10)
stream.width, stream.height, stream.pix_fmt = 64, 64, "yuv420p"
for _ in range(3):
    for packet in stream.encode(av.VideoFrame.from_ndarray(np.zeros((64, 64, 3), np.uint8), format="rgb24")):
        out.mux(packet)
for packet in stream.encode():
    out.mux(packet)
out.close()
"""


def _stderr(mode: str, tmp_path) -> str:
    proc = subprocess.run([sys.executable, "-c", ENCODE, mode, str(tmp_path / f"{mode}.mp4")],
                          capture_output=True, text=True, check=True)
    assert (tmp_path / f"{mode}.mp4").stat().st_size > 0
    return proc.stderr


def test_quiet_libav_silences_x264_after_the_default_callback_is_restored(tmp_path):
    assert "libx264 @" in _stderr("loud", tmp_path)  # what users saw: x264's per-file statistics
    assert "libx264 @" not in _stderr("quiet", tmp_path)


def test_a_generation_prints_no_third_party_noise(tmp_path):
    """Before: ~100 lines of x264 statistics and mp4 muxer notes, a "Map: 100%" bar per episode and matplotlib's
    INFO lines per plotted axis, for a 2-episode shard."""
    args = ["generate", "--town", "procedural", "--episodes", "2", "--frames-per-episode", "6", "--vehicles", "3",
            "--workers", "1", "--episodes-per-shard", "2", "--seed", "3", "--out", str(tmp_path / "gen")]
    proc = subprocess.run([sys.executable, "-m", "data_engine.cli", *args], capture_output=True, text=True,
                          env={**os.environ, "HF_HUB_OFFLINE": "1", "MPLBACKEND": "Agg"})
    assert proc.returncode == 0, proc.stderr[-2000:]
    for noise in ("@ 0x", "Map:", "matplotlib", "examples/s"):
        assert noise not in proc.stderr, noise
    assert "shard-000-0000" in proc.stderr  # our own progress bar is still there
