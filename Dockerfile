# handeye daemon on Debian 12. The package list lives in scripts/install-deps.sh only; the image
# runs that script instead of repeating it.
#   docker build -t handeye .
#   docker run -p 8080:8080 -v handeye-data:/var/lib/handeye handeye
FROM debian:12

COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN /src/scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*

COPY . /src
WORKDIR /src
RUN rm -rf build \
 && cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DHANDEYE_BUILD_TESTS=OFF -DHANDEYE_BUILD_BENCH=OFF \
 && cmake --build build --target handeye \
 && install -m 0755 build/server/handeye /usr/local/bin/handeye \
 && install -D -m 0644 config/handeye.json /etc/handeye/handeye.json

# The container's loopback is useless from outside: listen on every interface, keep the data in
# a volume. Set HANDEYE_TOKEN when the port is reachable from a network.
ENV HANDEYE_LISTEN=0.0.0.0:8080 \
    HANDEYE_DATA_DIR=/var/lib/handeye
VOLUME /var/lib/handeye
EXPOSE 8080
STOPSIGNAL SIGTERM
CMD ["handeye", "serve", "--config", "/etc/handeye/handeye.json"]
