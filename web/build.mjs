// Bundles the page (src/main.js with three.js from node_modules) into the Python
// package's static folder, with index.html and style.css: the page then needs no
// network at all. Run by `npm run build` (the Makefile does it before pip install).
import { build } from "esbuild";
import { copyFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, "..", "python", "laban", "view", "static");
mkdirSync(out, { recursive: true });
await build({
  entryPoints: [join(here, "src", "main.js")],
  bundle: true,
  minify: true,
  format: "iife",
  target: ["es2020"],
  outfile: join(out, "view.js"),
  legalComments: "linked",
  logLevel: "warning",
});
for (const name of ["index.html", "style.css"]) {
  copyFileSync(join(here, name), join(out, name));
}
console.log(`bundled the page into ${out}`);
