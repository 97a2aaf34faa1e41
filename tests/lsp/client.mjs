// A session with `skelc lsp` driven by Microsoft's own LSP client library
// (the npm package `vscode-languageserver-protocol`, the protocol layer of
// VS Code's language client), so that the framing, the message shapes and
// the lifecycle are judged by an implementation other than skelc's.
//
//   node tests/lsp/client.mjs CLIENT_DIR SKELC FILE.skel
//
// CLIENT_DIR is the folder npm installed the package into. FILE.skel is
// opened as written, then broken, then repaired. One line on stdout:
//
//   SKELC_LSP {"initialize": ..., "opened": [...], "broken": [...], "repaired": [...],
//              "symbols": [...], "hover": ..., "formatting": [...], "exit": CODE}
//
// Exits 1 when the session fails (a timeout, a protocol error).
import { spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { createRequire } from "node:module";
import { join, resolve } from "node:path";
import { pathToFileURL } from "node:url";

const [dir, skelc, file] = process.argv.slice(2);
const require = createRequire(join(dir, "package.json"));
const protocol = require("vscode-languageserver-protocol/node");

const server = spawn(skelc, ["lsp"], { stdio: ["pipe", "pipe", "ignore"] });
const exited = new Promise((done) => server.on("exit", (code) => done(code)));
const connection = protocol.createProtocolConnection(
    new protocol.StreamMessageReader(server.stdout),
    new protocol.StreamMessageWriter(server.stdin),
);

// Each publishDiagnostics in arrival order, for whoever waits for the next.
const published = [];
let wake = () => {};
connection.onNotification(protocol.PublishDiagnosticsNotification.type, (params) => {
    published.push(params);
    wake();
});
connection.onRequest(protocol.RegistrationRequest.type, () => null);
connection.onRequest(protocol.ConfigurationRequest.type, (params) => params.items.map(() => null));
connection.listen();

async function nextDiagnostics(uri) {
    const deadline = Date.now() + 20000;
    for (;;) {
        const index = published.findIndex((p) => p.uri === uri);
        if (index >= 0) {
            return published.splice(index, 1)[0].diagnostics;
        }
        if (Date.now() > deadline) {
            throw new Error(`no diagnostics for ${uri} within 20 s`);
        }
        await new Promise((done) => {
            wake = done;
            setTimeout(done, 200);
        });
    }
}

const brief = (diagnostics) =>
    diagnostics.map((d) => ({ code: d.code, severity: d.severity, range: d.range }));

try {
    const path = resolve(file);
    const uri = pathToFileURL(path).href;
    const text = readFileSync(path, "utf8");
    const initialize = await connection.sendRequest(protocol.InitializeRequest.type, {
        processId: process.pid,
        rootUri: pathToFileURL(resolve(path, "..")).href,
        capabilities: {
            textDocument: {
                publishDiagnostics: { relatedInformation: true },
                documentSymbol: { hierarchicalDocumentSymbolSupport: true },
                hover: { contentFormat: ["markdown", "plaintext"] },
            },
            general: { positionEncodings: ["utf-16"] },
        },
        workspaceFolders: null,
    });
    await connection.sendNotification(protocol.InitializedNotification.type, {});
    await connection.sendNotification(protocol.DidOpenTextDocumentNotification.type, {
        textDocument: { uri, languageId: "skel", version: 1, text },
    });
    const opened = await nextDiagnostics(uri);
    const symbols = await connection.sendRequest(protocol.DocumentSymbolRequest.type, {
        textDocument: { uri },
    });
    // The first joint's name: where its `joint NAME` starts, plus one.
    const lines = text.split("\n");
    const line = lines.findIndex((l) => /^\s*joint\s+\w/.test(l));
    const character = lines[line].indexOf("joint") + "joint ".length + 1;
    const hover = await connection.sendRequest(protocol.HoverRequest.type, {
        textDocument: { uri },
        position: { line, character },
    });
    const formatting = await connection.sendRequest(protocol.DocumentFormattingRequest.type, {
        textDocument: { uri },
        options: { tabSize: 4, insertSpaces: true },
    });
    // A joint whose rule names a marker that does not exist, at the end.
    const broken = text.replace(/^(\s*joint\s+\w+\s*=\s*)/m, "$1NO_SUCH_MARKER_ + ");
    await connection.sendNotification(protocol.DidChangeTextDocumentNotification.type, {
        textDocument: { uri, version: 2 },
        contentChanges: [{ text: broken }],
    });
    const brokenDiagnostics = await nextDiagnostics(uri);
    await connection.sendNotification(protocol.DidChangeTextDocumentNotification.type, {
        textDocument: { uri, version: 3 },
        contentChanges: [{ text }],
    });
    const repaired = await nextDiagnostics(uri);
    await connection.sendRequest(protocol.ShutdownRequest.type);
    await connection.sendNotification(protocol.ExitNotification.type);
    const exit = await exited;
    const summary = {
        initialize: {
            name: initialize.serverInfo?.name,
            capabilities: Object.keys(initialize.capabilities).sort(),
        },
        opened: brief(opened),
        broken: brief(brokenDiagnostics),
        repaired: brief(repaired),
        symbols: symbols.map(function tree(s) {
            return { name: s.name, kind: s.kind, children: (s.children ?? []).map(tree) };
        }),
        hover: hover && (typeof hover.contents === "string" ? hover.contents : hover.contents.value),
        formatting,
        exit,
    };
    console.log("SKELC_LSP " + JSON.stringify(summary));
    process.exit(0);
} catch (error) {
    console.error(`lsp client: ${error.stack ?? error}`);
    server.kill();
    process.exit(1);
}
