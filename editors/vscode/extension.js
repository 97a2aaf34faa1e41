// The VS Code client of skelc's language server: it starts `skelc lsp`
// (the binary named by the setting `skelc.path`) on stdio for `.skel`
// files, and restarts it when that setting changes. Everything the editor
// shows (diagnostics, outline, definitions, hover, completion, formatting)
// comes from the server; this file only starts and stops it.
"use strict";

const vscode = require("vscode");
const { LanguageClient, State } = require("vscode-languageclient/node");

/** @type {LanguageClient | undefined} */
let client;
/** @type {vscode.OutputChannel | undefined} */
let output;

/** The server command: `skelc lsp`, with the configured binary. */
function serverOptions() {
  const configured = vscode.workspace.getConfiguration("skelc").get("path");
  const command = typeof configured === "string" && configured.trim() !== "" ? configured.trim() : "skelc";
  // No `transport`: the client then speaks over the process's stdin and
  // stdout without adding a `--stdio` argument, which `skelc lsp` does not
  // take.
  const executable = { command, args: ["lsp"] };
  return { run: executable, debug: executable };
}

function clientOptions() {
  return {
    documentSelector: [
      { scheme: "file", language: "skel" },
      { scheme: "untitled", language: "skel" },
    ],
    synchronize: {
      // The project file and the captures change what the server reports.
      fileEvents: [
        vscode.workspace.createFileSystemWatcher("**/skelc.toml"),
        vscode.workspace.createFileSystemWatcher("**/*.{trc,c3d}"),
      ],
    },
    outputChannel: output,
  };
}

async function start() {
  const options = serverOptions();
  client = new LanguageClient("skelc", "skelc", options, clientOptions());
  try {
    await client.start();
  } catch (error) {
    const command = options.run.command;
    const choice = await vscode.window.showErrorMessage(
      `skelc: cannot start the language server \`${command} lsp\` (${error && error.message ? error.message : error}). ` +
        "Install skelc (`cargo install --path .` in its repository) or set `skelc.path` to the binary.",
      "Open settings"
    );
    if (choice === "Open settings") {
      vscode.commands.executeCommand("workbench.action.openSettings", "skelc.path");
    }
  }
}

async function stop() {
  const running = client;
  client = undefined;
  if (running && running.state !== State.Stopped) {
    await running.stop();
  }
}

async function restart() {
  await stop();
  await start();
}

/** @param {vscode.ExtensionContext} context */
async function activate(context) {
  output = vscode.window.createOutputChannel("skelc");
  context.subscriptions.push(output);
  context.subscriptions.push(vscode.commands.registerCommand("skelc.restartServer", restart));
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration((event) => {
      if (event.affectsConfiguration("skelc.path")) {
        restart();
      }
    })
  );
  await start();
}

function deactivate() {
  return stop();
}

module.exports = { activate, deactivate };
