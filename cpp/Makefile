# Builds the ricecal-bond driver (parallel-bond extension for LIGGGHTS 3.8).
#   make -C cpp            -> ../build/bin/ricecal-bond
#   make -C cpp clean
# The MPI compiler wrapper (LIGGGHTS headers include mpi.h); override with MPICXX=...
MPICXX   ?= mpicxx
CXXFLAGS ?= -O2
CXXFLAGS += -std=c++11 -Wall -Wextra -DOMPI_SKIP_MPICXX -DMPICH_SKIP_MPICXX
LIGGGHTS_INC ?= /usr/include/liggghts
LIBS     = -lliggghts
BUILD    = ../build
OBJDIR   = $(BUILD)/obj/ricecal_bond
BIN      = $(BUILD)/bin/ricecal-bond
SRC      = $(wildcard ricecal_bond/*.cpp)
OBJ      = $(patsubst ricecal_bond/%.cpp,$(OBJDIR)/%.o,$(SRC))
HDR      = $(wildcard ricecal_bond/*.h)

all: $(BIN)

$(BIN): $(OBJ)
	@mkdir -p $(dir $@)
	$(MPICXX) $(CXXFLAGS) -o $@ $(OBJ) $(LIBS)

# LIGGGHTS headers are system headers: their own warnings are not ours.
$(OBJDIR)/%.o: ricecal_bond/%.cpp $(HDR)
	@mkdir -p $(OBJDIR)
	$(MPICXX) $(CXXFLAGS) -isystem $(LIGGGHTS_INC) -c $< -o $@

clean:
	rm -rf $(OBJDIR) $(BIN)

.PHONY: all clean
