#!/usr/bin/env python3
"""Screenshots of a `subshade view` page in Firefox, through Marionette
(Firefox's own remote protocol, built in: no geckodriver needed).

usage: firefox_shot.py [--headless] W H URL OUT.png [URL OUT.png ...]

Starts Firefox with a fresh profile, sizes the viewport to W x H, and for each
URL loads it (via about:blank, so that a new fragment reloads the page), waits
for the page's ready state and writes the viewport's PNG; prints per URL the
page's own timings (milliseconds from navigation to the first finished frame,
and spent decoding the mesh data) for bench/view_big.sh.  Exit status 0 when
every picture was written; 3 when the browser has no WebGL (the reason on
stderr); 1 on any other failure.  Python's standard library only.
"""
import base64
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time


class Marionette:
    """The protocol: messages are "LENGTH:JSON"; a command is
    [0, id, name, params], its answer [1, id, error, result]."""

    def __init__(self, port):
        self.sock = socket.create_connection(('127.0.0.1', port), timeout=120)
        self.buf = b''
        self.id = 0
        self.recv()  # the server's greeting

    def recv(self):
        while b':' not in self.buf:
            self.more()
        n, rest = self.buf.split(b':', 1)
        self.buf = rest
        while len(self.buf) < int(n):
            self.more()
        msg, self.buf = self.buf[:int(n)], self.buf[int(n):]
        return json.loads(msg)

    def more(self):
        chunk = self.sock.recv(1 << 20)
        if not chunk:
            raise RuntimeError('Firefox closed the Marionette connection')
        self.buf += chunk

    def __call__(self, name, params=None):
        self.id += 1
        data = json.dumps([0, self.id, name, params or {}]).encode()
        self.sock.sendall(str(len(data)).encode() + b':' + data)
        answer = self.recv()
        if answer[2]:
            raise RuntimeError('%s: %s' % (name, answer[2].get('message', answer[2])))
        return answer[3]


STATE = ('return [document.documentElement.dataset.state || "", '
         '(document.getElementById("ss-status") || {}).textContent || ""]')


def main(argv):
    headless = '--headless' in argv
    args = [a for a in argv if a != '--headless']
    if len(args) < 4 or len(args) % 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 1
    w, h = int(args[0]), int(args[1])
    jobs = list(zip(args[2::2], args[3::2]))
    profile = tempfile.mkdtemp(prefix='ss-firefox-')
    with open(os.path.join(profile, 'user.js'), 'w') as f:
        # port 0: Firefox picks a free one and writes it to MarionetteActivePort;
        # no updates, telemetry or first-run pages in the test's profile
        for pref in ('"marionette.port", 0', '"app.update.disabledForTesting", true',
                     '"toolkit.telemetry.reportingpolicy.firstRun", false',
                     '"datareporting.policy.dataSubmissionEnabled", false',
                     '"browser.shell.checkDefaultBrowser", false',
                     '"webgl.force-enabled", true'):
            f.write('user_pref(%s);\n' % pref)
    cmd = [os.environ.get('SS_FIREFOX', 'firefox-esr'), '--marionette', '--no-remote',
           '--profile', profile, 'about:blank']
    if headless:
        cmd.insert(1, '--headless')
    log = open(os.path.join(profile, 'firefox.log'), 'w')
    proc = subprocess.Popen(cmd, stdout=log, stderr=log)
    status = 1
    try:
        port = None
        for _ in range(600):
            try:
                with open(os.path.join(profile, 'MarionetteActivePort')) as f:
                    port = int(f.read())
                break
            except (OSError, ValueError):
                if proc.poll() is not None:
                    raise RuntimeError('Firefox exited with status %d' % proc.returncode)
                time.sleep(0.1)
        if port is None:
            raise RuntimeError('Firefox did not open its Marionette port')
        m = Marionette(port)
        m('WebDriver:NewSession', {'capabilities': {'alwaysMatch': {'acceptInsecureCerts': False}}})
        # the window's frame: size the window so that the viewport is w x h
        for _ in range(3):
            inner = m('WebDriver:ExecuteScript', {'script': 'return [innerWidth, innerHeight]', 'args': []})['value']
            if inner == [w, h]:
                break
            rect = m('WebDriver:GetWindowRect')
            m('WebDriver:SetWindowRect', {'width': rect['width'] + w - inner[0],
                                          'height': rect['height'] + h - inner[1]})
        if inner != [w, h]:
            raise RuntimeError('the viewport is %dx%d, not %dx%d' % (inner[0], inner[1], w, h))
        for url, out in jobs:
            m('WebDriver:Navigate', {'url': 'about:blank'})
            m('WebDriver:Navigate', {'url': url})
            for _ in range(1200):
                state, text = m('WebDriver:ExecuteScript', {'script': STATE, 'args': []})['value']
                if state == 'ready' or 'error' in text:
                    break
                time.sleep(0.05)
            if state != 'ready':
                if 'WebGL' in text:
                    print('no WebGL in this Firefox: %s' % text.strip().splitlines()[0], file=sys.stderr)
                    status = 3
                    break
                raise RuntimeError('%s: the page did not get ready: %s' % (url, text.strip()[:400]))
            times = m('WebDriver:ExecuteScript', {'script': 'const d = document.documentElement.dataset; '
                                                  'return [d.readyMs || "", d.decodeMs || ""]', 'args': []})['value']
            print('%s ready_ms %s decode_ms %s' % (url, times[0], times[1]))
            png = base64.b64decode(m('WebDriver:TakeScreenshot', {'full': False})['value'])
            with open(out + '.tmp', 'wb') as f:
                f.write(png)
            os.replace(out + '.tmp', out)
        else:
            status = 0
        m('Marionette:Quit')
    except (RuntimeError, OSError, ValueError) as e:
        print('firefox_shot: %s' % e, file=sys.stderr)
    finally:
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        log.close()
        if status != 0:
            with open(os.path.join(profile, 'firefox.log')) as f:
                sys.stderr.write(''.join(l for l in f if 'WebGL' in l or 'error' in l.lower())[:2000])
        shutil.rmtree(profile, ignore_errors=True)
    return status


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
