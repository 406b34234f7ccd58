"""CACN: conflict resolution by cooperative collision avoidance based on a complex network.

Written into BlueSky's plugins folder by ``python -m cacn.bluesky install``. In BlueSky:
``PLUGINS LOAD CACN``, then ``RESO CACN``. The resolution itself is the Python package
``cacn`` (``cacn.bluesky.resolution``): this file only registers it.
"""
from cacn.bluesky.resolution import CACN  # noqa: F401  (defines the RESO method CACN)


def init_plugin():
    config = {
        "plugin_name": "CACN",
        "plugin_type": "sim",
    }
    return config
