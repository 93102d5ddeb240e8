// Starts `ksmc lsp` for .mln and .db files (vscode-languageclient over stdio).
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const config = vscode.workspace.getConfiguration("ksmc");
  const command = config.get("path", "ksmc");
  client = new LanguageClient(
    "ksmc",
    "ksmc",
    { command, args: ["lsp"] },
    {
      documentSelector: [
        { scheme: "file", language: "mln" },
        { scheme: "file", language: "mlndb" },
      ],
      initializationOptions: {
        dialect: config.get("dialect"),
        model: config.get("model"),
        disabledWarnings: config.get("disabledWarnings"),
        enabledWarnings: config.get("enabledWarnings"),
      },
      synchronize: { configurationSection: "ksmc" },
    }
  );
  context.subscriptions.push(client);
  client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
