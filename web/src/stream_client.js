// A run's live stream over WebSocket: text frames are parsed by shapes.streamEvent, binary ones
// by decodeVoxelFrame. After a dropped connection it reconnects with exponential backoff; the
// server then starts again with `hello` and a snapshot, which the listener rebuilds from.

import { decodeVoxelFrame } from './stream_decoder.js';
import { streamEvent } from './shapes.js';

/** Delay [ms] before reconnect attempt n (0-based): 0.5 s doubling up to 10 s. */
export function backoffDelay(attempt, { first = 500, max = 10000 } = {}) {
  return Math.min(max, first * 2 ** Math.max(0, attempt));
}

export class StreamClient {
  /**
   * @param endpoint {url, protocols} from api.streamEndpoint
   * @param handlers {onEvent(event), onVoxels(frame), onState(state, detail)}; state is
   *   connecting | open | reconnecting | closed | error.
   */
  constructor(endpoint, handlers) {
    this.endpoint = endpoint;
    this.handlers = handlers;
    this.attempt = 0;
    this.stopped = false;
    this.finished = false;
    this.connect();
  }

  connect() {
    this.handlers.onState('connecting', '');
    let ws;
    try {
      ws = new WebSocket(this.endpoint.url, this.endpoint.protocols);
    } catch (e) {
      this.handlers.onState('error', String(e.message || e));
      return;
    }
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.attempt = 0;
      this.handlers.onState('open', '');
    };
    ws.onmessage = (m) => {
      if (typeof m.data === 'string') {
        const ev = streamEvent(m.data);
        if (ev.type === 'finished') this.finished = true;
        this.handlers.onEvent(ev);
      } else {
        let frame;
        try {
          frame = decodeVoxelFrame(m.data);
        } catch (e) {
          this.handlers.onState('error', e.message);
          return;
        }
        this.handlers.onVoxels(frame);
      }
    };
    ws.onclose = (e) => {
      if (this.ws !== ws) return;
      if (this.stopped || this.finished) {
        this.handlers.onState('closed', e.reason || '');
        return;
      }
      const delay = backoffDelay(this.attempt++);
      this.handlers.onState('reconnecting', `connection lost; reconnecting in ${(delay / 1000).toFixed(1)} s`);
      this.timer = setTimeout(() => this.connect(), delay);
    };
    ws.onerror = () => {};  // onclose follows and decides
  }

  close() {
    this.stopped = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close(1000, 'client closed');
  }
}
