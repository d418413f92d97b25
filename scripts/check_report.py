#!/usr/bin/env python3
"""Opens report.html files in headless Chromium, as a reader at 1280 px would, and checks what
they see: every figure (inline SVG or image) loads with a non-zero size inside the page once every
fold is opened, nothing makes the page scroll sideways (wide tables scroll inside their own box),
every sortable table sorts when its first header is clicked, and no script error.

    scripts/check_report.py results/reference/report.html [...]
    scripts/check_report.py --self-test   # a broken page must fail every check

Chromium runs the page with a probe script injected at the top of <head> (it records script
errors) and one at the end of <body> (it measures the page once loaded) and prints the DOM; the
probe's findings come back as JSON in one element. Exit status 1 on any failed check, 2 when
Chromium or a file is missing.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

WIDTH, HEIGHT = 1280, 1600

HEAD_PROBE = """<script>window.__reportErrors=[];
window.addEventListener('error',function(e){window.__reportErrors.push(String(e.message||e.type)+' '+String((e.target&&e.target.src)||''))},true);</script>"""

BODY_PROBE = """<script>(function(){
function key(s){var m=s.trim().match(/^[-+]?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?/i);return m?parseFloat(m[0]):null}
function sorts(t){
  var before=Array.prototype.map.call(t.tBodies[0].rows,function(r){return r.cells[0]?r.cells[0].textContent:''});
  t.tHead.rows[0].cells[0].click();
  var after=Array.prototype.map.call(t.tBodies[0].rows,function(r){return r.cells[0]?r.cells[0].textContent:''});
  if(after.length!==before.length)return false;
  for(var i=1;i<after.length;i++){var a=key(after[i-1]),b=key(after[i]);
    if(a!==null&&b!==null&&a>b)return false;if(a===null&&b!==null)return false;}
  return true;
}
function check(){
  document.querySelectorAll('details').forEach(function(d){d.open=true});
  var unsorted=[];
  document.querySelectorAll('table.sortable').forEach(function(t,i){
    if(t.tBodies.length&&t.tBodies[0].rows.length>2&&t.tHead&&!sorts(t))unsorted.push('table '+i+' ('+t.tHead.rows[0].cells[0].textContent+')');
  });
  var width=document.documentElement.clientWidth;
  var figures=[],bad=[];
  document.querySelectorAll('svg,img').forEach(function(el){
    if(el.tagName.toLowerCase()==='svg'&&el.parentElement&&el.parentElement.closest('svg'))return;
    var r=el.getBoundingClientRect();
    var name=(el.tagName+' '+(el.getAttribute('src')||el.getAttribute('aria-label')||figures.length)).slice(0,80);
    figures.push(name);
    var loaded=el.tagName.toLowerCase()==='img'?(el.complete&&el.naturalWidth>0):true;
    if(!loaded||r.width<1||r.height<1||r.right>width+0.5)bad.push(name+' ('+Math.round(r.width)+'x'+Math.round(r.height)+', right '+Math.round(r.right)+', loaded '+loaded+')');
  });
  var out=document.createElement('pre');
  out.id='report-check';
  out.textContent=JSON.stringify({errors:window.__reportErrors,viewport:width,
    scroll_width:document.documentElement.scrollWidth,figures:figures.length,bad_figures:bad,
    sortable:document.querySelectorAll('table.sortable').length,unsorted:unsorted});
  document.body.appendChild(out);
}
if(document.readyState==='complete')check();else window.addEventListener('load',check);
})();</script>"""

BROKEN_PAGE = """<!DOCTYPE html><html><head><meta charset="utf-8"></head><body>
<div style="width:2000px">too wide</div><img src="missing.png" alt="missing">
<svg width="0" height="0"></svg><script>undefinedFunction();</script>
<table class="sortable"><thead><tr><th>n</th></tr></thead><tbody><tr><td>3</td></tr><tr><td>1</td></tr><tr><td>2</td></tr></tbody></table>
<details><summary>folded</summary><svg width="0" height="0"></svg></details></body></html>"""


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    sys.exit("check_report: Chromium not found (Debian: apt-get install chromium)")


def probe(browser, page, workdir):
    """The probe's findings on `page` (HTML text), served from `workdir` so relative links work."""
    html = re.sub(r"(<head[^>]*>)", lambda m: m.group(1) + HEAD_PROBE, page, count=1)
    html = html.replace("</body>", BODY_PROBE + "</body>") if "</body>" in html else html + BODY_PROBE
    fd, path = tempfile.mkstemp(suffix=".html", dir=workdir, prefix=".report-check-")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(html)
        with tempfile.TemporaryDirectory() as profile:
            run = subprocess.run(
                [browser, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={profile}", f"--window-size={WIDTH},{HEIGHT}",
                 "--virtual-time-budget=5000", "--dump-dom", "file://" + os.path.abspath(path)],
                capture_output=True, text=True, timeout=120)
    finally:
        os.unlink(path)
    found = re.search(r'<pre id="report-check">(.*?)</pre>', run.stdout, re.S)
    if not found:
        return None, run.stderr[-2000:]
    text = found.group(1).replace("&quot;", '"').replace("&lt;", "<").replace("&gt;", ">").replace("&amp;", "&")
    return json.loads(text), ""


def failures(result):
    out = []
    if result["errors"]:
        out.append(f"script or load errors: {result['errors']}")
    if result["scroll_width"] > result["viewport"]:
        out.append(f"the page scrolls sideways: {result['scroll_width']} px wide in a {result['viewport']} px window")
    if result["bad_figures"]:
        out.append(f"figures not shown inside the page: {result['bad_figures']}")
    if result["unsorted"]:
        out.append(f"tables that do not sort on a click of their first header: {result['unsorted']}")
    return out


def check_file(browser, path):
    try:
        page = open(path, encoding="utf-8").read()
    except OSError as e:
        print(f"{path}: cannot read: {e}")
        sys.exit(2)
    result, err = probe(browser, page, os.path.dirname(os.path.abspath(path)))
    if result is None:
        print(f"{path}: the probe did not report (Chromium's stderr: {err})")
        return False
    bad = failures(result)
    status = "ok" if not bad else "FAILED"
    print(f"{path}: {status}: {result['figures']} figures, {result['sortable']} sortable tables, page {result['scroll_width']} px in {result['viewport']} px, {len(result['errors'])} script errors")
    for b in bad:
        print(f"  {b}")
    return not bad


def self_test(browser):
    """The broken page must fail all three checks, or the checks check nothing."""
    with tempfile.TemporaryDirectory() as d:
        result, err = probe(browser, BROKEN_PAGE, d)
    if result is None:
        print(f"self-test: the probe did not report ({err})")
        return False
    bad = failures(result)
    want = ["script or load errors", "scrolls sideways", "figures not shown", "do not sort"]
    missed = [w for w in want if not any(w in b for b in bad)]
    print(f"self-test: the broken page fails {len(want) - len(missed)} of {len(want)} checks" + (f"; missed: {missed}" if missed else ""))
    return not missed


def main(args):
    if not args:
        print(__doc__)
        return 2
    browser = chromium()
    ok = self_test(browser) if args == ["--self-test"] else all([check_file(browser, p) for p in args])
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
