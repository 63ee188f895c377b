"""Shared pytest options."""


def pytest_addoption(parser):
    # tests/test_codegen.py: rewrite tests/golden/ from the current generator instead of comparing.
    parser.addoption("--regen-golden", action="store_true", default=False,
                     help="regenerate the golden files of tests/test_codegen.py")
