"""Drop repeated inline <script> bodies from every page.

sphinx-thebe 0.3 adds its configuration as an inline script during ``env-before-read-docs``; with
Sphinx 7.4 that script lands on each page twice, and the second ``const THEBE_JS_URL`` is a
JavaScript error ("Identifier has already been declared") in every browser console.
"""


def _dedupe(app, pagename, templatename, context, doctree):
    seen, kept = set(), []
    for script in context.get("script_files", []):
        # Inline scripts come with filename None or "" depending on how they were added.
        key = (str(getattr(script, "filename", script) or ""), tuple(sorted(getattr(script, "attributes", {}).items())))
        if key in seen:
            continue
        seen.add(key)
        kept.append(script)
    if "script_files" in context:
        context["script_files"][:] = kept


def setup(app):
    app.connect("html-page-context", _dedupe, priority=900)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
