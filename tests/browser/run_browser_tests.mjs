// Runs one browser test file with node's test runner, after checking that
// the system Chromium and playwright-core are there. When either is missing
// the test is skipped (exit 77, CTest's SKIP_RETURN_CODE) with a message;
// under CI=true that is a failure.
//   node run_browser_tests.mjs viewer.test.mjs
import { spawnSync } from "node:child_process";
import { existsSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { chromiumPath } from "./support.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const file = process.argv[2];
if (!file) {
  console.error("usage: node run_browser_tests.mjs TEST_FILE");
  process.exit(2);
}
const missing = [];
if (!existsSync(chromiumPath())) missing.push("Chromium (" + chromiumPath() + "; Debian package chromium)");
if (!existsSync(join(here, "node_modules", "playwright-core"))) {
  missing.push("playwright-core (npm ci --prefix tests/browser)");
}
if (missing.length > 0) {
  const message = "browser tests need " + missing.join(" and ");
  if (process.env.CI === "true") {
    console.error("FAILED: CI=true but " + message);
    process.exit(1);
  }
  console.log("SKIPPED: " + message + " (make deps installs both)");
  process.exit(77);
}
const result = spawnSync(process.execPath, ["--test", "--test-reporter=spec", join(here, file)], { stdio: "inherit" });
process.exit(result.status ?? 1);
