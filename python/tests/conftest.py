import os
import pathlib

import pytest

SOURCE = pathlib.Path(os.environ.get("VEHSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE


@pytest.fixture(scope="session")
def terrain():
    import vehsim

    cache = {}

    def load(letter):
        if letter not in cache:
            cache[letter] = vehsim.World.load(str(SOURCE / "worlds" / "dd2438" / ("terrain%s.json" % letter)))
        return cache[letter]

    return load
