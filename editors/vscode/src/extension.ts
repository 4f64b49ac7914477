// The client side of the c3c extension: starts `c3c lsp` (the `c3c.path` setting) over stdio
// for `.c3` files; every feature is the server's.
import * as vscode from "vscode";
import { LanguageClient, LanguageClientOptions, ServerOptions, TransportKind } from "vscode-languageclient/node";

let client: LanguageClient | undefined;

export async function activate(context: vscode.ExtensionContext): Promise<void> {
  const command = vscode.workspace.getConfiguration("c3c").get<string>("path") || "c3c";
  const serverOptions: ServerOptions = { command, args: ["lsp"], transport: TransportKind.stdio };
  const clientOptions: LanguageClientOptions = {
    documentSelector: [{ scheme: "file", language: "c3" }],
    synchronize: { fileEvents: vscode.workspace.createFileSystemWatcher("**/{*.c3,c3c.toml}") },
  };
  client = new LanguageClient("c3c", "c3c language server", serverOptions, clientOptions);
  context.subscriptions.push(client);
  await client.start();
}

export async function deactivate(): Promise<void> {
  if (client) {
    await client.stop();
  }
}
