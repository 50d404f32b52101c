"""Keep libav's (FFmpeg's) per-file messages out of what a user sees.

PyAV's ``av.logging.set_level`` only filters PyAV's own log callback, and LeRobot's video encoder
calls ``av.logging.restore_default_callback()`` after every file; from then on libav prints through
its default callback at its global threshold (INFO: x264's per-file statistics, the mp4 muxer's
notes), thousands of lines over a generation. PyAV has no call for that threshold, so it is set in
the libavutil PyAV loaded (ctypes: dlopen of an already loaded library returns the same handle).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import glob
import logging
import os

logger = logging.getLogger(__name__)

AV_LOG_ERROR = 16  # libavutil/log.h


def _libavutil_path() -> str | None:
    import av

    # A manylinux wheel bundles its FFmpeg next to the package (site-packages/av.libs/libavutil-<hash>.so.N).
    bundled = sorted(glob.glob(os.path.join(os.path.dirname(os.path.dirname(av.__file__)), "av.libs",
                                            "libavutil-*.so*")))
    return bundled[0] if bundled else ctypes.util.find_library("avutil")


def quiet_libav(level: int = AV_LOG_ERROR) -> bool:
    """Errors only, from PyAV's callback and from libav's default one; False if libavutil was not found."""
    import av

    av.logging.set_level(av.logging.ERROR)
    path = _libavutil_path()
    if path is None:
        logger.debug("libavutil not found; libav's default logging stays at its own level")
        return False
    ctypes.CDLL(path).av_log_set_level(level)
    return True
