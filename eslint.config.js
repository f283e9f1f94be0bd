// ESLint over the web app (web/src), the browser tests (tests/e2e), the setup and bench
// scripts (scripts/*.mjs, typed by JSDoc: tsconfig.scripts.json) and the Playwright and Vite
// configs: typescript-eslint's strict rules with type information (strictTypeChecked).
// Import cycles in web/src (type-only imports included) are madge's to find: npm run lint
// runs both. Two rules take an option, argued in docs/choices.md ("Strict lint").
import js from "@eslint/js";
import tseslint from "typescript-eslint";

export default tseslint.config(
  { ignores: ["dist/", "public/", "node_modules/", ".venv/", "pysim/", "eslint.config.js"] },
  js.configs.recommended,
  ...tseslint.configs.strictTypeChecked,
  {
    languageOptions: {
      parserOptions: {
        project: ["./tsconfig.json", "./web/src/worker/tsconfig.json", "./tsconfig.node.json", "./tsconfig.scripts.json"],
        tsconfigRootDir: import.meta.dirname,
      },
    },
    rules: {
      // `_name` marks a value left out on purpose (a destructured field that is dropped)
      "@typescript-eslint/no-unused-vars": ["error", { argsIgnorePattern: "^_", varsIgnorePattern: "^_" }],
      // DOM listeners take async functions that report their own errors
      "@typescript-eslint/no-misused-promises": ["error", { checksVoidReturn: { arguments: false, attributes: false } }],
      // numbers in a template are the page's words ("iteration 3 of 10"); other values are not
      "@typescript-eslint/restrict-template-expressions": ["error", { allowNumber: true }],
      // `(e) => el.remove()` returns nothing useful, and says so by its shape
      "@typescript-eslint/no-confusing-void-expression": ["error", { ignoreArrowShorthand: true }],
    },
  },
  {
    // scripts/*.mjs and the lanes run in plain Node (and the lanes' page code in the page): their
    // globals (process, console, window) are the type checker's
    files: ["scripts/**/*.mjs", "tests/lanes/**/*.mjs"],
    rules: { "no-undef": "off" },
  },
  {
    // a feature's cell is built from named parts, each one job (issue 23): no function
    // longer than a screen
    files: ["web/src/features/**/*.ts"],
    rules: { "max-lines-per-function": ["error", { max: 80, skipBlankLines: true, skipComments: true }] },
  },
);
