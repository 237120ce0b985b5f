"""docs/python.md's tour runs as written (doctest over the whole file)."""

import doctest

from conftest import source_path


def test_the_tour_runs():
    failures, tried = doctest.testfile(source_path("docs", "python.md"), module_relative=False,
                                       optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert tried > 30 and failures == 0
