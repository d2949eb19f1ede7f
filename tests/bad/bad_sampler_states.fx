texture tex;
sampler s = sampler_state
{
    Texture = <tex>;
    Filter = MIN_MAG_MIP_SMOOTH;
    AddressU = Repeat;
    Sharpness = 2;
};
sampler t = sampler_state
{
    Texture = <missingTexture>;
};
