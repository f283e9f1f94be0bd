// ESLint over the web app (web/src), the browser tests (tests/e2e) and the Playwright and
// Vite configs: typescript-eslint's recommended rules with type information. Import
// cycles in web/src (type-only imports included) are madge's to find: npm run lint runs both.
import js from "@eslint/js";
import tseslint from "typescript-eslint";

export default tseslint.config(
  { ignores: ["dist/", "public/", "node_modules/", ".venv/", "scripts/", "pysim/", "eslint.config.js"] },
  js.configs.recommended,
  ...tseslint.configs.recommendedTypeChecked,
  {
    languageOptions: {
      parserOptions: {
        project: ["./tsconfig.json", "./web/src/worker/tsconfig.json", "./tsconfig.node.json"],
        tsconfigRootDir: import.meta.dirname,
      },
    },
    rules: {
      // `_name` marks a value left out on purpose (a destructured field that is dropped)
      "@typescript-eslint/no-unused-vars": ["error", { argsIgnorePattern: "^_", varsIgnorePattern: "^_" }],
      // DOM listeners take async functions that report their own errors
      "@typescript-eslint/no-misused-promises": ["error", { checksVoidReturn: { arguments: false, attributes: false } }],
    },
  },
  {
    // a feature's cell is built from named parts, each one job (issue 23): no function
    // longer than a screen
    files: ["web/src/features/**/*.ts"],
    rules: { "max-lines-per-function": ["error", { max: 80, skipBlankLines: true, skipComments: true }] },
  },
);
