# Rosshaun on Debian 12, installed by the same script a newcomer runs (./rosshaun setup).
FROM debian:bookworm

ENV DEBIAN_FRONTEND=noninteractive LANG=C.UTF-8
RUN apt-get update -qq && apt-get install -y -qq --no-install-recommends ca-certificates git sudo \
    && rm -rf /var/lib/apt/lists/*

WORKDIR /rosshaun
# deps first, so the package layer is cached while the sources change
COPY deps/ deps/
COPY rosshaun ./
RUN ./rosshaun deps
COPY . .
RUN ./rosshaun setup && rm -rf /var/lib/apt/lists/*

ENV ROS_MASTER_URI=http://robot:11311
CMD ["bash", "-c", "source devel/setup.bash && roslaunch rosshaun_bringup rosshaun.launch"]
