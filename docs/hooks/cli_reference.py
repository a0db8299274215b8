"""mkdocs hook of the documentation site.

``cli.md`` holds, between the markers ``<!-- cli-reference -->`` and
``<!-- end cli-reference -->``, a reference of every command and option of ``cablestatics``,
generated from the click commands themselves and committed, so that it reads on GitHub too.
The site build fails when it is stale (and so does ``tests/test_docs.py``).

Run ``python docs/hooks/cli_reference.py --write`` to write the reference into ``cli.md``, and
without ``--write`` to print it.
"""

from __future__ import annotations

import html
import inspect
import sys
from pathlib import Path
from typing import Any

import click

MARKER = "<!-- cli-reference -->"
END = "<!-- end cli-reference -->"
CLI_MD = Path(__file__).resolve().parent.parent / "cli.md"


def walk(command: click.Command, path: tuple[str, ...]) -> list[tuple[tuple[str, ...], Any]]:
    """Every command under ``command`` (itself first), depth first, subcommands sorted."""
    found: list[tuple[tuple[str, ...], Any]] = [(path, command)]
    if isinstance(command, click.Group):
        ctx = click.Context(command, info_name=path[-1])
        for name in command.list_commands(ctx):
            sub = command.get_command(ctx, name)
            if sub is not None and not sub.hidden:
                found += walk(sub, (*path, name))
    return found


def _context(path: tuple[str, ...], command: click.Command, root: click.Command) -> click.Context:
    ctx = click.Context(root, info_name=path[0], **root.context_settings)
    node = root
    for name in path[1:]:
        assert isinstance(node, click.Group)
        sub = node.get_command(ctx, name)
        assert sub is not None
        ctx = click.Context(sub, info_name=name, parent=ctx, **sub.context_settings)
        node = sub
    return ctx


def _cell(text: str) -> str:
    return html.escape(" ".join(text.split()), quote=False).replace("|", "\\|")


def _paragraphs(text: str | None) -> str:
    """Click help text as markdown paragraphs (``\\b`` blocks kept as they are written)."""
    if not text:
        return ""
    blocks = []
    for block in inspect.cleandoc(text).split("\n\n"):
        if block.startswith("\b"):
            lines = block.splitlines()[1:]
            blocks.append("\n".join(f"    {line}" for line in lines))
        else:
            blocks.append(html.escape(" ".join(block.split()), quote=False))
    return "\n\n".join(blocks)


def _default(param: click.Parameter, ctx: click.Context) -> str:
    if isinstance(param, click.Option) and (param.is_flag or param.count):
        return ""
    value = param.get_default(ctx, call=False)
    if value is None or callable(value) or value == () or type(value).__name__ == "Sentinel":
        return ""
    return f"`{value}`"


def _option_row(param: click.Option, ctx: click.Context) -> str:
    # Short names first, in a fixed order: click keeps the help option's names in a set.
    ordered = sorted([*param.opts, *param.secondary_opts], key=lambda n: n.startswith("--"))
    names = ", ".join(f"`{name}`" for name in ordered)
    value = "" if param.is_flag or param.count else f"`{param.make_metavar(ctx)}`"
    return f"| {names} | {value} | {_default(param, ctx)} | {_cell(param.help or '')} |"


def render_command(path: tuple[str, ...], command: click.Command, root: click.Command) -> str:
    """The reference of one command: heading, help, usage, arguments and options."""
    ctx = _context(path, command, root)
    lines = [f"## `{' '.join(path)}`", ""]
    text = _paragraphs(command.help)
    if text:
        lines += [text, ""]
    lines += ["```text", command.get_usage(ctx), "```", ""]
    params = [p for p in command.get_params(ctx) if not getattr(p, "hidden", False)]
    arguments = [p for p in params if isinstance(p, click.Argument)]
    if arguments:
        lines += ["| argument | required |", "|---|---|"]
        lines += [
            f"| `{p.make_metavar(ctx)}` | {'yes' if p.required else 'no'} |" for p in arguments
        ]
        lines.append("")
    options = [p for p in params if isinstance(p, click.Option)]
    if options:
        lines += ["| option | value | default | description |", "|---|---|---|---|"]
        lines += [_option_row(p, ctx) for p in options]
        lines.append("")
    if isinstance(command, click.Group):
        subs = [
            name
            for name in command.list_commands(ctx)
            if not getattr(command.get_command(ctx, name), "hidden", False)
        ]
        if subs:
            listed = ", ".join(f"[`{name}`](#{_anchor((*path, name))})" for name in subs)
            lines += [f"Commands: {listed}.", ""]
    return "\n".join(lines)


def _anchor(path: tuple[str, ...]) -> str:
    """The id mkdocs gives the heading of a command (its ``toc`` slug)."""
    return "-".join(path)


def render(root: click.Command | None = None, name: str = "cablestatics") -> str:
    """The reference of every command under ``root`` (by default the ``cablestatics`` CLI)."""
    if root is None:
        from cablestatics.cli import cli

        root = cli
    return "\n".join(render_command(path, cmd, root) for path, cmd in walk(root, (name,)))


def committed(markdown: str) -> str:
    """The reference between the markers of ``cli.md``'s text ``markdown``."""
    if MARKER not in markdown or END not in markdown:
        raise ValueError(f"cli.md lost its markers {MARKER} ... {END}")
    return markdown.split(MARKER, 1)[1].split(END, 1)[0].strip("\n")


def write(path: Path = CLI_MD) -> None:
    """Put the generated reference between the markers of ``path``."""
    text = path.read_text()
    committed(text)  # the markers are there
    head, rest = text.split(MARKER, 1)
    tail = rest.split(END, 1)[1]
    path.write_text(f"{head}{MARKER}\n{render()}\n{END}{tail}")


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any, **kwargs: Any) -> str:
    """Check that the committed reference of ``cli.md`` is today's (the build fails if not), and
    leave its markers out of the page."""
    if page.file.src_uri != "cli.md":
        return markdown
    if committed(markdown) != render().strip("\n"):
        raise ValueError("docs/cli.md is stale: run python docs/hooks/cli_reference.py --write")
    return markdown.replace(MARKER + "\n", "").replace(END, "")


if __name__ == "__main__":
    if "--write" in sys.argv[1:]:
        write()
    else:
        print(render())
