// Preloaded (NODE_OPTIONS=--import) to run the JS client as on Debian 12's Node 18, which has no global
// `crypto`: the development machines have a newer Node, where the client's tests alone would not show it.
delete globalThis.crypto;
