"""mkdocs hook of the documentation site.

In ``cli.md`` the marker ``<!-- cli-reference -->`` is replaced by a reference of every command
and option of ``cablestatics``, generated from the click commands themselves, so a command or an
option added to the CLI appears in the docs without editing them.

Run ``python docs/hooks/cli_reference.py`` to print the generated reference.
"""

from __future__ import annotations

import html
import inspect
from typing import Any

import click

MARKER = "<!-- cli-reference -->"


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
    names = ", ".join(f"`{name}`" for name in [*param.opts, *param.secondary_opts])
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


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any, **kwargs: Any) -> str:
    """Put the generated CLI reference in place of the marker of ``cli.md``."""
    if page.file.src_uri == "cli.md":
        if MARKER not in markdown:
            raise ValueError(f"cli.md lost its marker {MARKER}")
        return markdown.replace(MARKER, render())
    return markdown


if __name__ == "__main__":
    print(render())
