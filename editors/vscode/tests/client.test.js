// The client's own logic, run with Node outside VS Code: `vscode` and
// `vscode-languageclient/node` are replaced by stand-ins that record what
// the extension asks of them. It checks that activation starts `skelc lsp`
// (no `--stdio`: the server takes none) with the binary of `skelc.path`,
// for `.skel` documents, watching `skelc.toml` and the captures; that
// changing `skelc.path` restarts the server with the new binary; and that a
// server that cannot start is reported with a pointer to the setting.
// Run by tests/vscode_grammar.rs: `node tests/client.test.js`.
"use strict";

const assert = require("assert");
const Module = require("module");
const path = require("path");

const State = { Stopped: 1, Running: 2, Starting: 3 };
const clients = [];
const errors = [];
const commands = {};
let configured = undefined;
let onConfiguration = undefined;
let failStart = false;

class FakeClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(this, { id, name, serverOptions, clientOptions, state: State.Stopped, stops: 0 });
    clients.push(this);
  }
  async start() {
    if (failStart) {
      throw new Error("spawn nosuch ENOENT");
    }
    this.state = State.Running;
  }
  async stop() {
    this.stops += 1;
    this.state = State.Stopped;
  }
}

const vscode = {
  workspace: {
    getConfiguration: (section) => ({ get: (key) => (section === "skelc" && key === "path" ? configured : undefined) }),
    createFileSystemWatcher: (glob) => ({ glob, dispose() {} }),
    onDidChangeConfiguration: (listener) => {
      onConfiguration = listener;
      return { dispose() {} };
    },
  },
  window: {
    createOutputChannel: (name) => ({ name, dispose() {} }),
    showErrorMessage: async (message) => {
      errors.push(message);
      return undefined;
    },
  },
  commands: {
    registerCommand: (id, run) => {
      commands[id] = run;
      return { dispose() {} };
    },
    executeCommand: async () => undefined,
  },
};

const load = Module._load;
Module._load = function (request, ...rest) {
  if (request === "vscode") {
    return vscode;
  }
  if (request === "vscode-languageclient/node") {
    return { LanguageClient: FakeClient, State };
  }
  return load.call(this, request, ...rest);
};

const settle = () => new Promise((resolve) => setTimeout(resolve, 10));

async function main() {
  const extension = require(path.join(__dirname, "..", "extension.js"));
  const manifest = require(path.join(__dirname, "..", "package.json"));
  const context = { subscriptions: [] };
  await extension.activate(context);

  assert.strictEqual(clients.length, 1, "activation starts one client");
  const first = clients[0];
  assert.deepStrictEqual(first.serverOptions.run, { command: "skelc", args: ["lsp"] });
  assert.deepStrictEqual(first.serverOptions.debug, first.serverOptions.run);
  assert.strictEqual(first.state, State.Running);
  const languages = first.clientOptions.documentSelector.map((s) => s.language);
  assert.ok(languages.every((l) => l === "skel") && languages.length > 0, "for .skel documents");
  const watched = first.clientOptions.synchronize.fileEvents.map((w) => w.glob);
  assert.ok(watched.includes("**/skelc.toml"), `watches skelc.toml: ${watched}`);
  for (const contributed of manifest.contributes.commands) {
    assert.ok(commands[contributed.command], `registers ${contributed.command}`);
  }

  // A new `skelc.path` restarts the server with that binary.
  configured = "  /opt/skelc/bin/skelc ";
  onConfiguration({ affectsConfiguration: (section) => section === "skelc.path" });
  await settle();
  assert.strictEqual(first.stops, 1, "the old server is stopped");
  assert.strictEqual(clients.length, 2);
  assert.deepStrictEqual(clients[1].serverOptions.run, { command: "/opt/skelc/bin/skelc", args: ["lsp"] });
  // Other settings do not.
  onConfiguration({ affectsConfiguration: () => false });
  await settle();
  assert.strictEqual(clients.length, 2);

  // A server that cannot start is reported, naming the setting.
  failStart = true;
  configured = "nosuch";
  await commands["skelc.restartServer"]();
  assert.strictEqual(errors.length, 1);
  assert.ok(errors[0].includes("`nosuch lsp`") && errors[0].includes("skelc.path"), errors[0]);

  await extension.deactivate();
  console.log("client.test.js: ok");
}

main().catch((error) => {
  console.error(error);
  process.exit(1);
});
