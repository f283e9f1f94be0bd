// Where the app's files are served, as absolute URLs, from any folder of any host
// (docs/deploy.md). The build's `base` is relative ("./", vite.config.ts), so nothing
// names the site's root: a URL is made from the URL of the chunk that asks for it.
// Every chunk of the build (the page's and each worker's) sits in assets/, one folder
// below the app's root (index.html, pyodide/, pysim.zip, genomes/, sw.js); in dev mode
// (`vite`, base "/") the root is the server's.

/** The absolute URL of `path` (e.g. "pyodide/", "pysim.zip"), relative to the app's root. */
export function appURL(path: string): string {
  const base = import.meta.env.BASE_URL;
  return new URL(base === "./" ? `../${path}` : base + path, import.meta.url).href;
}
