#!/usr/bin/env node
// `bloodstream` on the command line (`npx bloodstream info FILE`): the compiled CLI. It never
// builds anything: in a checkout, `npm run build` (or `npm test`) makes dist/ first.
import { runCli } from "./main.js";

process.exitCode = await runCli(process.argv.slice(2));
