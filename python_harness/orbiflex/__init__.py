"""orbiflex: dynamics and control of orbiting flexible spacecraft as FMI 2.0 FMUs."""

__version__ = "0.1.0"


def __getattr__(name):
    """``orbiflex.linearize``, imported on first use (it pulls in fmpy and python-control)."""
    if name == "linearize":
        from .linearization import linearize

        return linearize
    raise AttributeError(f"module 'orbiflex' has no attribute {name!r}")
