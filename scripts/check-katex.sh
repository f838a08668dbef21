#!/usr/bin/env bash
# Renders every LaTeX equation block of the examples' documentation with KaTeX under Node, exactly as
# katex-header.html renders it in a browser, and fails listing every block KaTeX rejects.
#
# Needs Node.js and npm (Debian's packages, or any recent Node); installs the KaTeX version the header pins into a
# temporary directory. Usage: scripts/check-katex.sh
set -euo pipefail
cd "$(dirname "$0")/.."

version=$(grep -o 'katex@[0-9.]*' katex-header.html | head -1 | cut -d@ -f2)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
npm install --silent --prefix "$work" "katex@$version" >/dev/null

# The documentation exactly as a user builds it, the header included.
RUSTDOCFLAGS="--html-in-header $PWD/katex-header.html" cargo doc -q --no-deps --examples

NODE_PATH="$work/node_modules" node - "${CARGO_TARGET_DIR:-$PWD/target}/doc" <<'JS'
const fs = require("fs");
const path = require("path");
const katex = require("katex");
const header = fs.readFileSync("katex-header.html", "utf8");
// The options the header passes to katex.render, read from it so the two cannot drift apart.
const options = Function(`return (${header.match(/katex\.render\([^,]+,[^,]+,\s*(\{[^}]*\})\s*\)/)[1]});`)();
options.throwOnError = true;
const decode = (s) => s.replace(/<[^>]*>/g, "").replace(/&lt;/g, "<").replace(/&gt;/g, ">").replace(/&quot;/g, '"')
  .replace(/&#39;/g, "'").replace(/&amp;/g, "&");
const files = [];
const walk = (dir) => fs.readdirSync(dir, { withFileTypes: true }).forEach((e) => {
  const p = path.join(dir, e.name);
  if (e.isDirectory()) walk(p); else if (e.name.endsWith(".html")) files.push(p);
});
walk(process.argv[2]);
let blocks = 0, failures = 0;
for (const file of files) {
  const html = fs.readFileSync(file, "utf8");
  for (const m of html.matchAll(/<pre class="language-math"><code>([\s\S]*?)<\/code><\/pre>/g)) {
    blocks++;
    try {
      katex.renderToString(decode(m[1]), options);
    } catch (e) {
      failures++;
      console.log(`${path.relative(process.argv[2], file)}: ${e.message.split("\n")[0]}`);
    }
  }
}
console.log(`${blocks} equation blocks in ${files.length} pages, ${failures} rejected by KaTeX`);
process.exit(failures > 0 || blocks === 0 ? 1 : 0);
JS
