"""Shared pytest options."""


def pytest_addoption(parser):
    # tests/codegen/test_codegen.py: rewrite tests/golden/ from the current generator instead
    # of comparing.
    parser.addoption("--regen-golden", action="store_true", default=False,
                     help="regenerate the golden files of tests/codegen/test_codegen.py")


def pytest_collection_modifyitems(config, items):
    """The Markdown pages' doctests (docs/, README.md) are in the slow tier."""
    import pytest

    for item in items:
        path = str(getattr(item, "path", ""))
        if path.endswith(".md"):
            item.add_marker(pytest.mark.slow)
