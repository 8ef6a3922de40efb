# CI-only override: the image build runs apt-get, which needs the host's network here (the
# compose bridge network cannot reach Debian's archive from these machines).
version: "3.8"
services:
  keys:
    build:
      network: host
