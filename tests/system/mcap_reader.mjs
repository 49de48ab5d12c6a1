// What the Node MCAP checks share (mcap_crosscheck.mjs, mcap_decode_check.mjs): require() of
// the npm packages npm_setup.sh installed in $MCAP_NODE_MODULES, and @mcap/core's indexed
// reader (summary, chunk and message indexes) on a file, read through a file handle.
import { createRequire } from "node:module";
import { open } from "node:fs/promises";

export const requireNpm = createRequire(process.env.MCAP_NODE_MODULES + "/");

// Returns { reader: McapIndexedReader, close: async () => void }; the caller closes the file
// when it has read what it needs.
export async function openIndexed(file) {
  const { McapIndexedReader } = requireNpm("@mcap/core");
  const handle = await open(file, "r");
  const readable = {
    size: async () => BigInt((await handle.stat()).size),
    read: async (offset, size) => {
      const buf = new Uint8Array(Number(size));
      await handle.read(buf, 0, Number(size), Number(offset));
      return buf;
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable });
  return { reader, close: () => handle.close() };
}
