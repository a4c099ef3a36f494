# mk/97-install.mk — install like a Debian package, and build that package.
#   install   PREFIX (default /usr/local) and DESTDIR (default empty), Debian-package places:
#               $(PREFIX)/bin/                      latctld, latctl-table, latctl-step,
#                                                   latctl-flash, latctl-replay
#               $(PREFIX)/share/latctl/dbc/         latctl.dbc
#               $(PREFIX)/share/latctl/tables/      every tables/NAME.toml and its solved NAME.bin
#               $(SYSTEMD_UNIT_DIR)/latctld.service (default /lib/systemd/system)
#               $(SYSCONF_DIR)/default/latctld      the unit's settings (default /etc)
#             the unit's ExecStart and the settings' file paths name $(PREFIX)
#   deb       build/deb/latctl_VERSION_ARCH.deb (dpkg-deb) of `install PREFIX=/usr` into a
#             staging root; the version is the file VERSION (the one place it is written)
#   test-install  tests/install/test_install.py: installs into a temporary DESTDIR and checks
#             the tree, the unit and settings, the .deb's control fields and contents list
# Nothing is started or enabled: a steering controller starts when its owner says so
# (systemctl enable --now latctld), so the package has no maintainer scripts.

PREFIX ?= /usr/local
DESTDIR ?=
SYSTEMD_UNIT_DIR ?= /lib/systemd/system
SYSCONF_DIR ?= /etc
LATCTL_VERSION := $(shell cat VERSION)
DEB_ARCH := $(shell dpkg --print-architecture 2>/dev/null || echo amd64)
DEB_ROOT := $(BUILD)/deb/root
DEB_FILE := $(BUILD)/deb/latctl_$(LATCTL_VERSION)_$(DEB_ARCH).deb
INSTALL_PROGRAMS := $(LATCTLD) $(TABLE_TOOL) $(STEP_TOOL) $(LATCTL_FLASH) $(LATCTL_REPLAY)
INSTALL_TABLES := $(sort $(wildcard tables/*.toml)) $(TABLE_BINS)
SHARE_DIR = $(PREFIX)/share/latctl

.PHONY: install deb test-install
install: $(INSTALL_PROGRAMS) $(INSTALL_TABLES) dbc/latctl.dbc host_tools/systemd/latctld.service \
         host_tools/systemd/latctld.env.example
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(SHARE_DIR)/dbc $(DESTDIR)$(SHARE_DIR)/tables \
	    $(DESTDIR)$(SYSTEMD_UNIT_DIR) $(DESTDIR)$(SYSCONF_DIR)/default
	install -m 0755 $(INSTALL_PROGRAMS) $(DESTDIR)$(PREFIX)/bin/
	install -m 0644 dbc/latctl.dbc $(DESTDIR)$(SHARE_DIR)/dbc/
	install -m 0644 $(INSTALL_TABLES) $(DESTDIR)$(SHARE_DIR)/tables/
	sed -e 's|/usr/bin/|$(PREFIX)/bin/|g' -e 's|/etc/default/|$(SYSCONF_DIR)/default/|g' \
	    host_tools/systemd/latctld.service > $(DESTDIR)$(SYSTEMD_UNIT_DIR)/latctld.service
	sed -e 's|/usr/share/latctl/|$(SHARE_DIR)/|g' host_tools/systemd/latctld.env.example \
	    > $(DESTDIR)$(SYSCONF_DIR)/default/latctld
	chmod 0644 $(DESTDIR)$(SYSTEMD_UNIT_DIR)/latctld.service $(DESTDIR)$(SYSCONF_DIR)/default/latctld

# The shared-library dependencies come from dpkg-shlibdeps over the installed programs (it
# wants a debian/control beside it: a scratch one in build/deb).
deb: VERSION
	rm -rf $(DEB_ROOT) $(DEB_FILE)
	$(MAKE) --no-print-directory install DESTDIR=$(CURDIR)/$(DEB_ROOT) PREFIX=/usr \
	    SYSTEMD_UNIT_DIR=/lib/systemd/system SYSCONF_DIR=/etc
	strip --strip-unneeded $(DEB_ROOT)/usr/bin/*  # Debian policy: installed programs are stripped
	install -d $(DEB_ROOT)/DEBIAN $(BUILD)/deb/debian
	printf 'Source: latctl\n\nPackage: latctl\nArchitecture: any\n' > $(BUILD)/deb/debian/control
	cd $(BUILD)/deb && dpkg-shlibdeps -O $(addprefix root/usr/bin/,$(notdir $(INSTALL_PROGRAMS))) \
	    | sed 's/^shlibs:Depends=//' > shlibs.txt
	{ echo "Package: latctl"; echo "Version: $(LATCTL_VERSION)"; echo "Architecture: $(DEB_ARCH)"; \
	  echo "Maintainer: latctl maintainers <latctl@localhost>"; echo "Section: misc"; \
	  echo "Priority: optional"; echo "Depends: $$(cat $(BUILD)/deb/shlibs.txt)"; \
	  echo "Installed-Size: $$(du -sk --exclude=DEBIAN $(DEB_ROOT) | cut -f1)"; \
	  echo "Description: LQR lateral steering controller on SocketCAN"; \
	  echo " latctld (the daemon, a systemd unit, not enabled), the gain-table generator, the"; \
	  echo " flash, step and replay tools, the CAN database and the default vehicle files and"; \
	  echo " gain tables under /usr/share/latctl."; } > $(DEB_ROOT)/DEBIAN/control
	echo /etc/default/latctld > $(DEB_ROOT)/DEBIAN/conffiles
	dpkg-deb --root-owner-group --build $(DEB_ROOT) $(DEB_FILE)

test-install: $(DEPS_STAMP) $(INSTALL_PROGRAMS) $(INSTALL_TABLES)
	$(VENV)/bin/pytest -q tests/install

TESTS += test-install
HELP_LINES += install:install-(PREFIX,-DESTDIR)-in-Debian-package-places \
              deb:build/deb/latctl_VERSION_ARCH.deb-with-dpkg-deb \
              test-install:install-into-a-DESTDIR-and-check-the-tree-and-the-.deb-contents
