"""The command-line reference, written at build time from the program's own argparse parser.

``docs/cli.md`` holds the marker ``<!-- cli-reference -->``; when Sphinx reads that page, the
marker is replaced by :func:`cli_reference` of :func:`orthoglide_cas.cli.build_parser`: a
table of the subcommands, then one section per subcommand with its usage line (as ``--help``
prints it), its description and each argument (``.. option::`` under ``.. program::``, so that
the index lists them per subcommand). Nothing is copied by hand, so the page cannot go stale:
a subcommand or option added to the parser appears at the next build.

Examples
--------
>>> import argparse
>>> parser = argparse.ArgumentParser(prog="demo", description="A demo.")
>>> sub = parser.add_subparsers(dest="command")
>>> run = sub.add_parser("run", help="run it", description="Run *it* once.")
>>> _ = run.add_argument("--count", type=int, default=1, help="how often (default %(default)s)")
>>> text = cli_reference(parser)
>>> "## `demo run`" in text and ".. option:: --count COUNT" in text
True
>>> "how often (default 1)" in text and r"Run \\*it\\* once." in text
True
"""

from __future__ import annotations

import argparse
import re

__all__ = ["MARKER", "cli_reference", "escape_rst", "setup"]

#: The line of ``cli.md`` that the generated reference replaces.
MARKER = "<!-- cli-reference -->"
_INLINE = re.compile(r"([\\*`|_])")
_OPTION = re.compile(r"(?<![\w`-])--?[A-Za-z][\w-]*")


def escape_rst(text: str) -> str:
    """``text`` as plain reStructuredText: no inline markup, no references, no substitutions.

    Parameters
    ----------
    text : str
        Any text, e.g. an argparse help string.

    Returns
    -------
    str
        ``text`` with each ``\\``, ``*``, `````, ``|`` and ``_`` escaped by a backslash.

    Examples
    --------
    >>> print(escape_rst("a*b `c` d_ |e|"))
    a\\*b \\`c\\` d\\_ \\|e\\|
    """
    return _INLINE.sub(r"\\\1", text)


def _literal_options(text: str, quote: str) -> str:
    """Option names in ``text`` (``--robot``, ``-h``) as code: Sphinx's smart quotes would
    print ``--`` as an en dash.

    Examples
    --------
    >>> _literal_options("for --robot, see -h", "`")
    'for `--robot`, see `-h`'
    """
    return _OPTION.sub(lambda m: f"{quote}{m.group(0)}{quote}", text)


def _subcommands(parser: argparse.ArgumentParser):
    """(name, help, subparser) of each subcommand, in the order they were added."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            helps = {choice.dest: choice.help or "" for choice in action._choices_actions}
            for name, sub in action.choices.items():
                yield name, helps.get(name, ""), sub


def _paragraphs(text: str | None, raw: bool) -> list[str]:
    """A description or epilog as rst lines: reflowed paragraphs, or a literal block (raw)."""
    if not text:
        return []
    if raw:
        return ["::", "", *(f"   {line}" for line in text.splitlines()), ""]
    out = []
    for para in re.split(r"\n\s*\n", text.strip()):
        out += [_literal_options(escape_rst(" ".join(para.split())), "``"), ""]
    return out


def _signature(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    """The argument as ``--help`` names it: ``--k K1 K2 K3``, ``-h, --help``, ``x y z``."""
    formatter = parser._get_formatter()
    invocation = formatter._format_action_invocation(action)
    return " ".join(invocation.split())


def _help(parser: argparse.ArgumentParser, action: argparse.Action) -> str:
    if not action.help:
        return ""
    return " ".join(parser._get_formatter()._expand_help(action).split())


def _arguments(parser: argparse.ArgumentParser, program: str) -> list[str]:
    raw = issubclass(parser.formatter_class, argparse.RawDescriptionHelpFormatter)
    lines = ["```{eval-rst}", f".. program:: {program}", ""]
    lines += _paragraphs(parser.description, raw)
    lines += [".. code-block:: text", "",
              *(f"   {line}" for line in parser.format_usage().rstrip().splitlines()), ""]
    for group in parser._action_groups:
        actions = [a for a in group._group_actions if a.help is not argparse.SUPPRESS
                   and not isinstance(a, argparse._SubParsersAction)]
        if not actions:
            continue
        lines += [f".. rubric:: {escape_rst(group.title or 'arguments')}", ""]
        if group.description:
            lines += _paragraphs(group.description, raw)
        for action in actions:
            lines += [f".. option:: {_signature(parser, action)}", ""]
            # the choices are in the signature already ({png,svg,pdf})
            text = _literal_options(escape_rst(_help(parser, action)), "``")
            lines += [f"   {text}" if text else "   (no description)", ""]
    lines += _paragraphs(parser.epilog, raw)
    lines.append("```")
    return lines


def cli_reference(parser: argparse.ArgumentParser) -> str:
    """The MyST Markdown of a reference for ``parser`` and each of its subcommands.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The program's parser, subcommands added (``add_subparsers``).

    Returns
    -------
    str
        A table of the subcommands, then the program's own options, then one ``##`` section
        per subcommand: its usage, description and arguments.
    """
    prog = parser.prog
    subs = list(_subcommands(parser))
    lines = ["| command | what it does |", "| --- | --- |"]
    for name, text, _ in subs:
        cell = _literal_options(text.replace("|", "\\|"), "`")
        lines.append(f"| [`{prog} {name}`](#cli-{name}) | {cell} |")
    lines += ["", f"## `{prog}`", "", *_arguments(parser, prog), ""]
    for name, text, sub in subs:
        lines += [f"({'cli-' + name})=", f"## `{prog} {name}`", ""]
        if text:
            lines += [f"{text[:1].upper()}{text[1:]}.", ""]
        lines += [*_arguments(sub, f"{prog} {name}"), ""]
    return "\n".join(lines)


def _source_read(app, docname, source):
    if MARKER in source[0]:
        from orthoglide_cas.cli import build_parser

        source[0] = source[0].replace(MARKER, cli_reference(build_parser()))


def setup(app):
    """Register the hook that fills in ``cli.md``'s reference when the page is read."""
    app.connect("source-read", _source_read)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
