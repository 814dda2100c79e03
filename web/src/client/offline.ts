// Offline and installable: registers the service worker that the build makes
// (vite-plugin-pwa's Workbox `generateSW`, configured in vite.config.ts), which
// precaches every file of the page on the first visit: the scripts, the
// workers, the wasm module, the creatures, paths and schemas. After that the
// page reloads, evolves, trains and loads every preset with the network off.
//
// Updates: a new version installs beside the old one and waits; the page says
// "A new version is ready" and its button switches over. The old version keeps
// serving its own files until then, and every tab reloads once the new one
// takes control, so no tab mixes files of two versions. Runs autosave, so the
// reload loses nothing; the page then says it was updated.
import { registerSW } from 'virtual:pwa-register';
import type { Notices } from './notices';

const UPDATED_KEY = 'evoswim-updated';

/** What the tests read (`__evoswim.offline()`). */
export interface OfflineView {
  /** A service worker is registered for this page. */
  registered: boolean;
  /** Every file is cached: the page works offline from now on. */
  ready: boolean;
  /** A new version waits to take over. */
  updateWaiting: boolean;
  /** This page is controlled by the service worker (served from its cache). */
  controlled: boolean;
  online: boolean;
}

export function initOffline(notices: Notices): () => OfflineView {
  const view = { registered: false, ready: false, updateWaiting: false };
  const state = (): OfflineView => ({ ...view, controlled: !!navigator.serviceWorker?.controller, online: navigator.onLine });
  if (!('serviceWorker' in navigator)) return state;

  try {
    if (sessionStorage.getItem(UPDATED_KEY)) {
      sessionStorage.removeItem(UPDATED_KEY);
      notices.set('update', 'evoswim was updated to its new version.');
    }
  } catch {
    // no session storage: no note
  }

  // Once an older version controlled this tab, a change of controller is an update: reload into it whole.
  let controlledBefore = navigator.serviceWorker.controller !== null;
  let reloading = false;
  navigator.serviceWorker.addEventListener('controllerchange', () => {
    if (controlledBefore && !reloading) {
      reloading = true;
      try {
        sessionStorage.setItem(UPDATED_KEY, '1');
      } catch {
        // the note is lost, not the update
      }
      location.reload();
    }
    controlledBefore = true;
  });

  const update = registerSW({
    immediate: true,
    onRegisteredSW: () => {
      view.registered = true;
      // A worker already active from an earlier visit: the files are cached.
      void navigator.serviceWorker.ready.then(() => {
        if (navigator.serviceWorker.controller) view.ready = true;
      });
    },
    onOfflineReady: () => {
      view.ready = true;
      notices.set('offline', 'Ready to work offline: the page, its workers, creatures and paths are saved in this browser.');
    },
    onNeedRefresh: () => {
      view.updateWaiting = true;
      notices.set('update', 'A new version of evoswim is ready. Runs are saved, so updating loses nothing.', {
        label: 'Update now',
        testid: 'update-now',
        run: () => {
          try {
            sessionStorage.setItem(UPDATED_KEY, '1');
          } catch {
            // the note is lost, not the update
          }
          void update(true);
        },
      });
    },
    onRegisterError: () => {
      // Service workers off (some private windows, some managed browsers): the page works, online only.
      notices.set('offline', 'This page will not work offline here: the browser does not let it keep a copy of itself.');
    },
  });

  const online = () => {
    if (navigator.onLine) notices.clear('network');
    // A page the service worker controls is served whole from its cache.
    else if (view.ready || navigator.serviceWorker.controller) notices.set('network', 'Offline: the page goes on from the copy saved in this browser.');
    else notices.set('network', 'Offline: files not yet saved in this browser cannot load.');
  };
  window.addEventListener('online', online);
  window.addEventListener('offline', online);
  if (!navigator.onLine) online();
  return state;
}
